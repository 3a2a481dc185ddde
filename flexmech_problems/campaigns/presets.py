"""Built-in campaign presets (the same content as ``studies/paper.toml`` and ``studies/quick.toml``).

Both budgets are in evaluations, so that every algorithm spends the same number:
``n_evals = 12500`` is exactly 250 generations of 50 for GA, SA, DE, PSO, ABC and AC (ACO_R's
archive k = 50 equals the population, so its first generation costs 50 as well), while ICA, whose
generations evaluate only the colonies (pop_size minus the surviving empires), runs the few
extra generations that bring it to the same 12,500 evaluations.
"""

from __future__ import annotations

import copy

__all__ = ["PRESETS", "preset_config"]

PAPER_ALGORITHMS = ["GA", "SA", "DE", "PSO", "ICA", "ABC", "AC"]

#: statistics options of every campaign unless its config says otherwise, and of both presets:
#: success threshold and qualitative thresholds (docs/campaigns.md)
DEFAULT_STATISTICS = {
    "success_threshold": 3e-4,
    "thresholds": [1e-2, 1e-3, 3e-4, 1e-4, 1e-6],
    "alpha": 0.05,
    "representative": "median",
    "qualitative": {"excellent": 3e-4, "moderated": 1e-2},
}

PRESETS = {
    "paper": {
        "campaign": {
            "name": "paper",
            "description": ("The paper's whole design (Section 5, Tables AII-AV): the four syntheses x the "
                            "seven algorithms x 100 seeds, population 50, 250 generations (12,500 evaluations)."),
            "problems": ["slider-crank-velocity", "slider-crank-displacement", "slider-crank-combined",
                         "four-bar-combined"],
            "algorithms": list(PAPER_ALGORITHMS),
            "seeds": 100,
            "seed_start": 1,
        },
        "budget": {"pop_size": 50, "n_evals": 12500},
        "statistics": copy.deepcopy(DEFAULT_STATISTICS),
    },
    "quick": {
        "campaign": {
            "name": "quick",
            "description": "CI smoke campaign: 2 syntheses x 7 algorithms x 3 seeds, population 10, 100 evaluations.",
            "problems": ["slider-crank-combined", "four-bar-combined"],
            "algorithms": list(PAPER_ALGORITHMS),
            "seeds": 3,
            "seed_start": 1,
        },
        "budget": {"pop_size": 10, "n_evals": 100},
        "statistics": copy.deepcopy(DEFAULT_STATISTICS),
    },
}


def preset_config(name: str) -> dict:
    """A deep copy of the configuration dict of preset ``name``."""
    if name not in PRESETS:
        raise ValueError(f"unknown campaign preset {name!r}; choose one of {', '.join(sorted(PRESETS))}")
    return copy.deepcopy(PRESETS[name])
