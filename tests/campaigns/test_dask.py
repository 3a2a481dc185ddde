"""A Dask distributed cluster (LocalCluster, 2 worker processes) gives the local run, bit for bit."""

import os

import pytest

from flexmech_problems.campaigns import ResultStore

from .conftest import best_by_key, summary_table

distributed = pytest.importorskip("distributed")


def test_dask_local_cluster_equals_the_local_run(tmp_path, reference):
    ref_campaign, ref_db = reference
    db = tmp_path / "dask.db"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        res = ref_campaign.run(db, scheduler=address)
    assert res.n_done == 24 and res.ok
    with ResultStore(db) as st:
        assert st.sessions("tiny")[0]["executor"] == f"dask:{address}"
        pids = {int(r["worker"].rsplit(":", 1)[1]) for r in st.runs("tiny")}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2                     # the cluster's worker processes ran them
    assert best_by_key(db, "tiny") == best_by_key(ref_db, "tiny")
    assert summary_table(ref_campaign, db) == summary_table(ref_campaign, ref_db)
