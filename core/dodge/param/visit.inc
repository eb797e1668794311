// Expands a parameter table (table.hpp) into calls on a visitor `v` for the fields of `p`, each
// with its YAML key (the field's name) and metadata:
//   v.number(key, field, unit, lower, upper, purpose)   double, int, Vec3
//   v.derived(key, field, unit, lower, upper, source, purpose)
//   v.flag(key, field, purpose)
//   v.choice(key, field, names, purpose)
//   v.section(key, field, purpose)                      calls visit_params(v', field)
// Include inside the body of visit_params, before the table; include undef.inc after it.
#define DODGE_PARAM(type, name, value, unit, lower, upper, purpose) \
  v.number(#name, p.name, unit, ::dodge::param::lower, ::dodge::param::upper, purpose);
#define DODGE_DERIVED(type, name, value, unit, lower, upper, source, purpose)               \
  v.derived(#name, p.name, unit, ::dodge::param::lower, ::dodge::param::upper, source, purpose);
#define DODGE_FLAG(name, value, purpose) v.flag(#name, p.name, purpose);
#define DODGE_CHOICE(type, name, value, names, purpose) v.choice(#name, p.name, names, purpose);
#define DODGE_SECTION(type, name, purpose) v.section(#name, p.name, purpose);
