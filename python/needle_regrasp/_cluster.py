"""Batches of independent jobs run in-process, on a Dask LocalCluster, or on an existing Dask
cluster; results come back in job order, each batch's once. A worker that dies loses only the
batches it was running: Dask runs them again elsewhere, and a batch's result is taken once."""

import contextlib
import sys


def add_cluster_args(parser):
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=0,
                       help="run on a Dask LocalCluster of N worker processes (0: in this one)")
    where.add_argument("--scheduler", default="",
                       help="run on an existing Dask cluster, tcp://HOST:PORT")


@contextlib.contextmanager
def client_for(args):
    """A dask.distributed Client for --workers / --scheduler, or None to run in-process."""
    if args.workers < 0:
        raise SystemExit("error: --workers must not be negative")
    if not args.workers and not args.scheduler:
        yield None
        return
    from distributed import Client, LocalCluster
    if args.scheduler:
        with Client(args.scheduler) as client:
            yield client
        return
    # One thread per worker: a worker's jobs hold one core; the processes hold the GIL apart.
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


def batches(count, size):
    return [list(range(i, min(count, i + size))) for i in range(0, count, size)]


def map_batches(client, fn, settings, batch_list, progress=True):
    """[fn(settings, batch) for batch in batch_list], in that order."""
    total = len(batch_list)
    out = [None] * total
    if client is None:
        for k, b in enumerate(batch_list):
            out[k] = fn(settings, b)
            _progress(k + 1, total, progress)
        return out
    from distributed import as_completed
    # pure=False: every batch is its own task even when two carry equal arguments.
    futures = [client.submit(fn, settings, b, pure=False, retries=2) for b in batch_list]
    index = {f.key: k for k, f in enumerate(futures)}
    done = 0
    for future in as_completed(futures):
        out[index[future.key]] = future.result()
        done += 1
        _progress(done, total, progress)
    return out


def _progress(done, total, show):
    if not show or not sys.stderr.isatty():
        return
    width = 40
    filled = width * done // max(1, total)
    sys.stderr.write("\r[%s%s] %d/%d batches" % ("#" * filled, " " * (width - filled), done, total))
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()
