# tests/replay: (being built)
