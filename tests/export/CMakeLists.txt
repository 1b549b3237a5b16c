# tests/export: (being built)
