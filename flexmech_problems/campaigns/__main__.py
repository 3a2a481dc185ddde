"""``python -m flexmech_problems.campaigns CONFIG.toml [--workers N] [--scheduler ADDRESS] ...``"""

import sys

from .cli import campaign_main

if __name__ == "__main__":
    sys.exit(campaign_main(prog="python -m flexmech_problems.campaigns"))
