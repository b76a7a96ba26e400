import sys

from friwalk_verify.cli import main

sys.exit(main())
