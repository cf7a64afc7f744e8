"""``python -m planar_kinematics.demo``: run the demo."""

import sys

from planar_kinematics.demo.session import main

sys.exit(main())
