"""``python -m flexmech_problems.studies``: deprecated, use ``python -m flexmech_problems.campaigns``."""

import sys

from ..campaigns.cli import campaign_main

if __name__ == "__main__":
    sys.exit(campaign_main(prog="python -m flexmech_problems.studies"))
