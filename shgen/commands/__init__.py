"""The commands: bake, emit, tradeoff and validate, each from typed options to files."""
