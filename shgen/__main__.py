from shgen.cli import main

raise SystemExit(main())
