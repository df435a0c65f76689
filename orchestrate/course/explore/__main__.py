"""``python -m orchestrate.course.explore explore quarter_car`` (same as ``orchestrate explore``)."""

import sys

from .command import main

sys.exit(main())
