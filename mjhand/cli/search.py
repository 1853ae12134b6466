"""``mjhand search``: search the thumb base over a space (a grid, or differential evolution)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mjhand.cli.common import EXIT_FAILED, EXIT_OK, hand_spec_from_flags, kapandji_settings
from mjhand.cli.parsers import (
    fresh_option,
    ik_options,
    json_option,
    out_option,
    parent,
    scheduler_option,
    space_option,
    spec_option,
    target_option,
    workers_option,
)
from mjhand.cli.values import Number
from mjhand.errors import MjhandError
from mjhand.names import SEARCH_METHODS


def _method_options() -> argparse.ArgumentParser:
    """The search method and the sizes of differential evolution."""
    method = parent()
    method.add_argument(
        "--method",
        choices=SEARCH_METHODS,
        default="grid",
        help="grid: every base of the space; de: differential evolution over its box",
    )
    method.add_argument(
        "--generations", type=Number(1, 10_000, integer=True), default=30, help="de: generations"
    )
    method.add_argument(
        "--population",
        type=Number(2, 1000, integer=True),
        default=10,
        help="de: population per dimension (4)",
    )
    return method


def add_parser(commands) -> None:
    """Add ``search`` to the subcommands ``commands``."""
    shortcut = parent()
    shortcut.add_argument(
        "--exact", action="store_true", help="no shortcut: the whole test on every base"
    )
    cluster = scheduler_option()
    search = commands.add_parser(
        "search",
        help="search the thumb base: Kapandji test, TOI and balance over a space",
        description="Every base of the space through the Kapandji test; the best is the "
        "highest TOI among those that pass with sigma_r under the threshold. Writes "
        "candidates.csv, best.json and PNG maps. Exit status 0 when a base is found, 1 "
        "when none passes.",
        parents=[
            spec_option(),
            space_option("search space TOML (default: mjhand's, scaled to the hand)"),
            out_option("output folder (default: search/<spec name>)"),
            shortcut,
            ik_options("pulp-to-target tolerance [mm]"),
            target_option(
                "NAME", "only these Kapandji targets, e.g. index_tip (repeatable; default: all 16)"
            ),
            _method_options(),
            workers_option("local processes for the Kapandji tests (default: all cores)"),
            cluster,
            fresh_option(),
            json_option("print best.json"),
        ],
    )
    search.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Search into the output folder (held against a second run); print the top bases."""
    from mjhand.lock import hold

    if args.method == "de" and args.exact:
        raise MjhandError("--exact: accepted only with --method grid")
    spec = hand_spec_from_flags(args.spec)
    # The folder first, before the heavy imports: a second run into it is refused at once.
    with hold(args.out or Path("search") / spec.name, fresh=args.fresh) as out:
        from mjhand.names import TARGETS
        from mjhand.search import default_space, load_space, top_table

        targets = tuple(args.target or TARGETS)
        space = load_space(args.space) if args.space is not None else default_space(spec)
        settings = {"settings": kapandji_settings(args), "targets": targets}
        result = _search_in(args, spec, space, out, settings)
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
    else:
        print(top_table(result))
        print(f"wrote {out}/candidates.csv, best.json and maps")
    return EXIT_OK if result.best is not None else EXIT_FAILED


def _search_in(args: argparse.Namespace, spec, space, out: Path, settings: dict):
    from mjhand.progress import Progress
    from mjhand.runner import Runner
    from mjhand.search import run_search, write_search
    from mjhand.search.journal import FILE as JOURNAL
    from mjhand.search.optimiser import run_optimiser

    with Runner(args.workers, args.scheduler) as runner:
        if args.method == "de":
            result = run_optimiser(
                spec,
                space,
                generations=args.generations,
                population=args.population,
                runner=runner,
                progress=Progress,
                **settings,
            )
        else:
            result = run_search(
                spec,
                space,
                exact=args.exact,
                runner=runner,
                journal=out / JOURNAL,
                progress=Progress,
                **settings,
            )
    write_search(result, out)
    return result
