from vilain_tamp.cli import main

raise SystemExit(main())
