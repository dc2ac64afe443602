"""optimize: design campaigns on the response surrogate, verified on the full model.

A campaign (``webgear/optimize/campaigns/*.toml``) states a base design, a design space, an objective,
constraints and budgets; the search runs optuna on the surrogate and the best distinct
candidates go to the full model with the Reynolds bearings. See docs/optimize.md.
"""

# a campaign's datasets use the learned bearing (dynamics.full's `bearing = "surrogate"`): the
# package's front door, webgear/__init__.py, registers it, and runs before any module of this one
