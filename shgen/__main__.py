from shgen.cli import run

run()
