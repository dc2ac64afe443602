"""The records a campaign's stages hand each other (webgear.optimize.stage_records): each
survives its JSON round trip; the files of a run (verification/rK.json, baseline.json, the
manifest's stage infos) read back to records that write the very same JSON; ``better`` keeps the
lower verified feasible objective."""

from __future__ import annotations

import json

import pytest

from webgear.optimize import stage_records as S


def _cand(i, obj, feasible=True, trial=None, disagrees=False):
    return S.Candidate(
        i, trial, {"ring.material": "peek", "ring.length_m": 0.01 + i * 1e-3}, obj + 0.01, 0.005, obj, (obj,),
        feasible, disagrees, ("ok",) * 3, ("period-1",) * 3,
        ({"name": "dlc_max", "value": 1.2, "limit": 1.6, "sense": "<=", "satisfied": True, "exact": False},),
        {"imbalance": obj}, {"imbalance": 0.005}, {"static_mesh_share_1": 0.5},
        ({"candidate": i, "quantity": "imbalance", "kind": "objective", "predicted": obj + 0.01, "verified": obj},))


def _round_trip(record):
    again = type(record).from_dict(json.loads(json.dumps(record.to_dict())))
    assert again == record
    assert json.dumps(again.to_dict()) == json.dumps(record.to_dict())


def test_every_stage_record_survives_its_round_trip():
    a, b = _cand(0, 0.05, trial=12), _cand(1, 0.02, feasible=False, disagrees=True)
    table = S.VerificationRecord(0, "reynolds", {"lyapunov": False}, 3.5, {"dlc_1": 0.01}, (a, b),
                                 {"tier": "harmonic", "pool": 6, "top_k": 2, "candidates": []})
    records = [
        S.SurrogateRecord("shipped", "the campaign's space is the shipped surrogate's", {"headline": {"x": 0.1}}),
        S.SurrogateRecord("trained", "--from-scratch", {"headline": None}, "surrogate-r0.pt", 48, 16, (12, 12)),
        a, b, table, S.VerificationRecord(-1, "reynolds", {}, 1.0, None, (a,)),
        S.BaselineRecord(a, b, {"dlc_1": 0.01}), S.BaselineRecord(a, None, None),
        S.SearchRecord("c-r0", 256, {"number": 3, "value": 0.04, "params": {"ring.length_m": 0.01}}),
        S.SearchRecord("c-r1", 64, None), S.Incumbent(0.05, a.params, 0, a),
        S.RecommendationRecord("complete", "recommended.toml", {"campaign": "c"}),
        S.RecommendationRecord("no feasible design", None)]
    for r in records:
        _round_trip(r)
    assert table.needs_refinement and not S.VerificationRecord(0, "r", {}, 0.0, None, (a,)).needs_refinement
    with pytest.raises(AttributeError):
        a.objective_verified = 0.0


def test_better_keeps_the_lowest_verified_feasible_objective():
    r0 = S.VerificationRecord(0, "reynolds", {}, 1.0, None, (_cand(0, 0.05), _cand(1, 0.01, feasible=False)))
    best = S.better(None, r0)
    assert best.objective == 0.05 and best.round == 0 and best.row.candidate == 0   # the infeasible 0.01 is not it
    r1 = S.VerificationRecord(1, "reynolds", {}, 1.0, None, (_cand(0, 0.03), _cand(1, 0.04)))
    assert S.better(best, r1).objective == 0.03 and S.better(best, r1).round == 1
    worse = S.VerificationRecord(2, "reynolds", {}, 1.0, None, (_cand(0, 0.09),))
    assert S.better(best, worse) is best
    assert S.better(best, S.VerificationRecord(3, "reynolds", {}, 1.0, None, ())) is best


def test_a_runs_files_read_back_to_records_that_write_the_same_json(campaign_run):
    run = campaign_run.run_dir
    for f in sorted((run / "verification").glob("r*.json")):
        d = json.loads(f.read_text())
        assert json.dumps(S.VerificationRecord.from_dict(d).to_dict()) == json.dumps(d)
    d = json.loads((run / "baseline.json").read_text())
    rec = S.BaselineRecord.from_dict(d)
    assert json.dumps(rec.to_dict()) == json.dumps(d)
    m = json.loads((run / "manifest.json").read_text())["stages"]
    assert json.dumps(S.BaselineRecord.from_dict(m["baseline"]["info"]).to_dict()) == json.dumps(m["baseline"]["info"])
    assert json.dumps(S.SurrogateRecord.from_dict(m["surrogate"]["info"]).to_dict()) == json.dumps(m["surrogate"]["info"])
    assert json.dumps(S.SearchRecord.from_dict(m["search-r0"]["info"]).to_dict()) == json.dumps(m["search-r0"]["info"])
    fin = S.RecommendationRecord.from_dict({**m["finish"]["info"], "summary": campaign_run.summary})
    assert fin.info() == m["finish"]["info"] and fin.status == campaign_run.status
    # each stage's record loads from the folder alone
    assert S.BaselineRecord.load(run) == rec == S.BaselineRecord.from_dict(m["baseline"]["info"])
    assert S.SurrogateRecord.load(run).source == "shipped" and S.SearchRecord.load(run, 0).trials == 256
    assert [t.round for t in S.VerificationRecord.load_all(run)] == [0]
    assert S.VerificationRecord.load(run, 0) == S.VerificationRecord.load_all(run)[0]
    loaded = S.RecommendationRecord.load(run)
    assert loaded.status == "complete" and loaded.recommended == "recommended.toml"
    assert loaded.summary["recommended"]["objective"] == campaign_run.summary["recommended"]["objective"]
    # the recommendation is the best verified feasible candidate of the rounds
    best = None
    for f in sorted((run / "verification").glob("r*.json")):
        best = S.better(best, S.VerificationRecord.from_dict(json.loads(f.read_text())))
    assert best.objective == campaign_run.summary["recommended"]["objective"]["verified"]
    assert dict(best.params) == campaign_run.summary["recommended"]["params"]


def test_a_round_is_a_list_of_stages_each_read_back_from_the_folder(campaign_run):
    """``campaign_stages``: a round is its search then its verification; a done stage's record
    loads from the run folder alone (what ``Runner.run_or_load`` returns on --resume), and reading
    writes nothing."""
    from webgear.optimize.campaign_stages import SearchStage, VerifyStage, round_stages
    from webgear.optimize.runfolder import RunFolder
    run = campaign_run.run_dir
    assert round_stages(1) == (SearchStage(1), VerifyStage(1))
    assert [s.name for s in round_stages(1)] == ["search-r1", "verify-r1"]
    before = (run / "manifest.json").read_bytes()
    folder = RunFolder(run, json.loads(before)["campaign_digest"], resume=True)
    search, verify = round_stages(0)
    assert folder.done(search.name) and folder.done(verify.name)
    assert search.load(folder) == S.SearchRecord.load(run, 0)
    assert search.load(folder).study == "located-r0"
    assert verify.load(folder) == S.VerificationRecord.load(run, 0)
    assert (run / "manifest.json").read_bytes() == before


def test_the_baseline_stage_loads_the_record_the_folder_holds(campaign_run):
    from webgear.optimize.campaign_stages import BaselineStage
    from webgear.optimize.runfolder import RunFolder
    run = campaign_run.run_dir
    folder = RunFolder(run, json.loads((run / "manifest.json").read_text())["campaign_digest"], resume=True)
    assert BaselineStage().name == "baseline" and folder.done("baseline")
    assert BaselineStage().load(folder) == S.BaselineRecord.load(run)
