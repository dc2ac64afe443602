"""The tiny dynamics.full spec the response-surrogate end-to-end tests generate: ten points over
the ring thickness and the timing error of the located design, with the cheapest settings that
still settle (constant mesh stiffness, 8 steps per mesh period, the short bearing), the smallest
training they run on it, and the in-process command line they call."""

TINY_TRAIN = ["--members", "2", "--epochs", "30", "--hidden", "8,8", "--cls-hidden", "4", "--holdout", "0.3"]
"""``webgear train response`` flags of the end-to-end tests: every step, in seconds."""


def run_cli(capsys, argv: list[str]) -> tuple[int, str, str]:
    """``webgear ARGV`` in this process: (exit code, stdout, stderr)."""
    from webgear.cli.main import main
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def tiny_spec(name: str, seed: int) -> dict:
    return {
        "dataset": {"name": name, "evaluator": "dynamics.full", "n_points": 10, "seed": seed,
                    "sampler": "sobol", "chunk_size": 10},
        "settings": {"base_design": "located", "bearing": "short",
                     "options": {"mesh": "constant", "transmission_error": False, "fluctuations": False},
                     "solver": {"lyapunov": False, "record_series": False, "steps_per_mesh": 8,
                                "min_window_periods": 8, "min_transient_periods": 10}},
        "variables": {"ring.thickness_m": {"low": 0.003, "high": 0.006, "unit": "m"},
                      "gear_pair.errors.timing_error_m": {"low": -1e-5, "high": 1e-5, "unit": "m"}},
    }
