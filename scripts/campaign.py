#!/usr/bin/env python3
"""Run a campaign (run files x seeds x variants x parameter sets) and write its table and plots.

    python scripts/campaign.py campaigns/schemes.yaml [--out out/campaigns/NAME] [--workers N]
                               [--scheduler tcp://HOST:8786] [--limit N] [--retry-failed] [--table-only]

Every case runs on the offline runner, whose truth is bit for bit the graph's
(``scripts/check_repeatable.py``). Finished cases are appended to
``OUT/cases.jsonl``; run the same command again after an interruption and
only the missing cases run (Ctrl-C or SIGTERM stop the workers at once; the
cases they were running run again next time). Locally the cases go to a process pool of
``--workers`` (default: the cores); with ``--scheduler`` to a Dask
distributed cluster (docs/CAMPAIGNS.md). Writes ``cases.csv``,
``summary.csv``, ``summary.md`` and ``plots/*.png`` to OUT.
"""
from __future__ import annotations

import argparse
import multiprocessing
import os
import pathlib
import signal
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from mecant_bringup.campaign import CampaignError, expand, load_campaign, run_campaign
from mecant_bringup.campaign_table import write_table


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('campaign', help='campaign file (YAML)')
    ap.add_argument('--out', help='output directory (default out/campaigns/NAME)')
    ap.add_argument('--workers', type=int, default=os.cpu_count() or 1, help='local processes (default: the cores)')
    ap.add_argument('--scheduler', help='address of a Dask distributed scheduler, e.g. tcp://10.0.0.5:8786')
    ap.add_argument('--limit', type=int, help='run at most N more cases, then write the table')
    ap.add_argument('--retry-failed', action='store_true', help='run the cases that raised again')
    ap.add_argument('--table-only', action='store_true', help='write the table from the cases done; run none')
    args = ap.parse_args(argv)
    try:
        c = load_campaign(args.campaign)
    except CampaignError as exc:
        print(f'campaign: {exc}', file=sys.stderr)
        return 2
    out = pathlib.Path(args.out or f'out/campaigns/{c.name}')
    total = len(expand(c))
    if not args.table_only:
        from tqdm import tqdm
        bar = tqdm(desc=c.name, unit='case')

        def progress(done, todo):
            bar.total = todo
            bar.update(1)
        t0 = time.perf_counter()
        if args.scheduler:
            from distributed import Client
            client = Client(args.scheduler)
            executor = client.get_executor(pure=False)
        else:
            executor = ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context('spawn'))
        signal.signal(signal.SIGTERM, _interrupt)
        try:
            ran, found = run_campaign(c, out, executor, limit=args.limit, retry_failed=args.retry_failed,
                                      progress=progress)
        except KeyboardInterrupt:
            bar.close()
            executor.shutdown(wait=False, cancel_futures=True)
            for child in multiprocessing.active_children():     # the pool's workers, mid-case
                child.terminate()
            print(f'\ninterrupted: the finished cases are in {out / "cases.jsonl"}; run again to complete',
                  file=sys.stderr)
            return 130
        finally:
            executor.shutdown(wait=True, cancel_futures=True)
            if args.scheduler:
                client.close()
        bar.close()
        wall = time.perf_counter() - t0
        print(f'{ran} case(s) run in {wall:.0f} s wall, {found} found done, {total} in the campaign')
    files = write_table(c, out)
    print('\n'.join(str(f) for f in files[:3]) + f'\n... and {len(files) - 3} plots in {out / "plots"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
