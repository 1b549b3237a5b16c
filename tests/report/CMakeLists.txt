# tests/report: (being built)
