"""Two batches graded at once never share a sandbox user id.

The per-job user ids are what ``RLIMIT_NPROC`` counts, so a process bomb in one
batch must not starve the kernels of another batch running beside it. Each batch
claims its ids with a lock held for its whole run (``grading.sandbox.claim_uids``);
another batch, in this process or another one, gets different ids, an id whose
processes still run is never handed out, and a released id is free again.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from flexjoint.grading import sandbox

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="per-job user ids need root")

HOLD = """
import sys, time
from flexjoint.grading import sandbox
claim = sandbox.claim_uids(2)
print(" ".join(map(str, claim.uids)), flush=True)
sys.stdin.read()          # hold the claim until the test closes stdin
claim.release()
"""


def test_two_claims_in_one_process_are_disjoint_and_release_frees_them():
    a = sandbox.claim_uids(2)
    b = sandbox.claim_uids(2)
    try:
        assert len(set(a.uids)) == 2 and len(set(b.uids)) == 2
        assert not set(a.uids) & set(b.uids), (a.uids, b.uids)
        assert all(sandbox.uid_claimed(u) for u in a.uids + b.uids)
    finally:
        a.release()
        b.release()
    assert not any(sandbox.uid_claimed(u) for u in a.uids + b.uids)


def test_a_batch_in_another_process_gets_other_ids():
    other = subprocess.Popen([sys.executable, "-c", HOLD], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, text=True)
    try:
        held = set(map(int, other.stdout.readline().split()))
        assert len(held) == 2
        mine = sandbox.claim_uids(2)
        try:
            assert not held & set(mine.uids), (held, mine.uids)
        finally:
            mine.release()
    finally:
        other.communicate("", timeout=30)
    assert not any(sandbox.uid_claimed(u) for u in held)  # its claim ended with it


def test_an_id_that_still_runs_a_process_is_not_handed_out():
    first = sandbox.claim_uids(1)
    uid = first.uids[0]
    first.release()
    # a leftover process of an earlier batch, still running as that id
    proc = subprocess.Popen(["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups",
                             "sleep", "30"])
    try:
        deadline = time.monotonic() + 10
        while uid not in sandbox.busy_uids() and time.monotonic() < deadline:
            time.sleep(0.05)
        claim = sandbox.claim_uids(2)
        try:
            assert uid not in claim.uids, claim.uids
        finally:
            claim.release()
    finally:
        proc.kill()
        proc.wait()
