"""The command line: ``fdi-drake run SCENARIO.yaml --out DIR`` and friends.

The parser is ``cli_parser.make_parser``; the handlers live by kind in ``cli_commands``
(single runs), ``cli_calibration`` and ``cli_calibrate_isolation`` (calibration and
commissioning) and ``cli_campaigns``; what they share in ``cli_common``.
"""

import os
import sys

from ..config.scenario import ScenarioError
from .cli_common import EXIT_FAILED, EXIT_USAGE, UsageError
from .cli_parser import make_parser
from .engine import EngineError

__all__ = ["EXIT_FAILED", "EXIT_USAGE", "UsageError", "main", "make_parser"]


def main(argv=None):
    args = make_parser().parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")  # the command line only writes figures to files
    try:
        return args.func(args)
    except (ScenarioError, UsageError) as e:
        print(f"fdi-drake: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except EngineError as e:
        print(f"fdi-drake: error: --{e.setting}: {e.problem}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("fdi-drake: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # stdout's reader went away (`fdi-drake ... | head`): stop quietly, and point
        # stdout at devnull so that the interpreter's final flush does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
