"""The campaign's last stage: the recommended design, summary.json and verification.csv
(``Runner.finish_stage`` of ``webgear.optimize.campaign``)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Protocol

from .campaign_points import write_verification_csv
from .solver import simulate_command, simulate_settings
from .stage_records import BaselineRecord, Json, RecommendationRecord

if TYPE_CHECKING:
    from webgear.physics.datagen.spec import DatasetSpec
    from webgear.physics.design import Design

    from .runfolder import RunFolder
    from .specs import CampaignSpec
    from .stage_records import Incumbent


class FinishRunner(Protocol):
    """What the finish stage asks of the campaign's runner (``webgear.optimize.campaign.Runner``),
    named by this protocol so that this module does not import the runner that imports it."""

    spec: CampaignSpec
    base: Design
    space_spec: DatasetSpec
    folder: RunFolder

    def begin_stage(self, stage: str) -> bool: ...

    def end_stage(self, info: Json, files: tuple[str, ...] = (), kept: tuple[str, ...] = ()) -> None: ...


def run_finish(runner: FinishRunner, best: Incumbent | None, rounds: list[Json],
               budget: Json | None = None) -> RecommendationRecord:
    """Stage 6 of the campaign ``runner`` (``campaign_stages.FinishStage``): write the recommended design
    (RUN_DIR/recommended.toml, when one verified feasible), summary.json (with ``budget``: the
    full-model evaluations given, spent and left, and why the rounds stopped) and verification.csv;
    the stage's record, its summary with the stage timings so far."""
    from .results import DesignReport, simulate_dict, summary, write_recommended, write_summary
    from .problem import SearchProblem
    runner.begin_stage("finish")
    base_info = BaselineRecord.from_dict(runner.folder.info("baseline"))
    problem = SearchProblem.from_spec(runner.spec, runner.space_spec.space, runner.base)
    bearing, solver = runner.spec.verification.bearing, runner.spec.solver
    command = simulate_command(runner.folder.file("recommended.toml"), bearing, solver)
    reports = {}
    for who, row in (("baseline", base_info.baseline), ("best_material", base_info.best_material),
                     ("recommended", best.row if best else None)):
        if row is None:
            continue
        design = problem.design(dict(row.params))
        path = None
        if who == "recommended":
            path = runner.folder.file("recommended.toml")
            write_recommended(path, design, made_by=f"webgear campaign {runner.spec.name} (round {best.round})\n"
                              f"verified values reproduced by: {command}",
                              base=runner.base, overwrite=True)   # the stage's own file, when it runs again
        reports[who] = DesignReport(name=who, predicted=dict(row.predicted_nominal),
                                    predicted_std=dict(row.predicted_nominal_std),
                                    verified=simulate_dict(design, simulate_settings(solver), bearing),
                                    objective={"predicted": row.objective_predicted,
                                               "predicted_std": row.objective_std,
                                               "verified": row.objective_verified},
                                    constraints=[dict(c) for c in row.constraints_verified], exact=dict(row.exact),
                                    path=str(path) if path else None,
                                    extra={"label": row.label, "params": dict(row.params)})
    data = summary(reports["baseline"], reports.get("recommended", reports["baseline"]), simulate_settings(solver),
                   extra={"campaign": runner.spec.name, "seed": runner.spec.seed, "objective_name": runner.spec.objective.output
                          + f" ({runner.spec.objective.kind})", "rounds": rounds,
                          "timings_s": runner.folder.timings(), "bearing": bearing,
                          "solver": dict(solver), "simulate_command": command if best is not None else None,
                          "budget": budget})
    if "recommended" not in reports:
        data["recommended"] = None
    if "best_material" in reports:
        data["best_material"] = reports["best_material"].to_dict()
    write_summary(runner.folder.file("summary.json"), data, overwrite=True)
    write_verification_csv(runner.folder, ["baseline"] + [f"r{r}" for r in range(len(rounds) + 1)])
    rec = RecommendationRecord("complete" if best is not None else "no feasible design",
                               "recommended.toml" if best else None, data, budget)
    made = ("summary.json", rec.recommended,
            "verification.csv" if runner.folder.file("verification.csv").exists() else None)
    runner.end_stage(rec.info(), files=tuple(f for f in made if f))
    return replace(rec, summary={**data, "timings_s": runner.folder.timings()})
