"""Proof that emitted snippets are right: compile them, run them, compare with numpy."""
