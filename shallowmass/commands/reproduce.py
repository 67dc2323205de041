"""``shallowmass reproduce --out DIR [--figures NAME ...]``: the paper's figures."""


def register(subparsers):
    """Add the subcommand to the ``shallowmass`` parser: the paper's figures into a directory.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The CLI's subparsers.
    """
    p = subparsers.add_parser(
        "reproduce",
        help="recompute the paper's figures (CSV tables + PNG plots) into a directory",
        description="Recompute the paper's figures: fig3/fig4 compare the series (2.16), the "
        "infinite integral (2.20) and the wrong finite integral (2.24) of the Green function.",
    )
    p.add_argument("--out", metavar="DIR", default="shallowmass-results", help="output directory (default: %(default)s)")
    p.add_argument("--figures", metavar="NAME", nargs="+", default=None, help="only these figures (default: all)")
    p.set_defaults(func=run)


def run(args):
    """Run ``shallowmass reproduce`` for the parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    int
        The exit status (0: success); errors propagate as shallowmass errors, which the
        CLI turns into one line and exit 2.
    """
    from ..paper.reproduce import reproduce

    reproduce(args.out, figures=args.figures, progress=lambda line: print(line, flush=True))
    return 0
