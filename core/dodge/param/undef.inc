// Ends a table's expansion (fields.inc, visit.inc).
#undef DODGE_PARAM
#undef DODGE_DERIVED
#undef DODGE_FLAG
#undef DODGE_CHOICE
#undef DODGE_SECTION
