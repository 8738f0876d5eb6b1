"""slidechain Python glue: one importable module per stage, nothing runs at import."""
