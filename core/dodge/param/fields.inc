// Expands a parameter table (table.hpp) into struct fields with their defaults. Include inside
// the struct, before the table; include undef.inc after it.
#define DODGE_PARAM(type, name, value, unit, lower, upper, purpose) type name = value;
#define DODGE_DERIVED(type, name, value, unit, lower, upper, source, purpose) type name = value;
#define DODGE_FLAG(name, value, purpose) bool name = value;
#define DODGE_CHOICE(type, name, value, names, purpose) type name = value;
#define DODGE_SECTION(type, name, purpose) type name{};
