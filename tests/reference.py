"""Field-by-field comparison of SGRProblem with the original implementation's numbers.

Used by test_reference.py on the compact copies in tests/data/ and, when ../shared is
present, by the slow full replay. Each function returns {field: (agree, compared)}.
"""

from __future__ import annotations

import numpy as np

from conftest import all_outputs
from pymoo_sgr import SGRProblem

IK_TOL = 1.5e-3  # cm: the original rounds distances (and IK) to 3 decimals
LEN_TOL = 1.5e-3  # cm
THETA_TOL = 1e-4  # deg


def _rate(ok: np.ndarray, mask: np.ndarray) -> tuple[int, int]:
    return int(np.count_nonzero(ok & mask)), int(np.count_nonzero(mask))


def evaluate_genes(problem: SGRProblem, genes: np.ndarray) -> dict[str, np.ndarray]:
    """Evaluate a stack of ψ through the public pymoo interface."""
    X = problem.x_from_psi(genes)
    return all_outputs(problem, X)


def compare_oracle(problem: SGRProblem, ref: dict[str, np.ndarray]) -> dict[str, tuple]:
    """Agreement with the oracle records (skipping the SPEC's deliberate deviations)."""
    out = evaluate_genes(problem, ref["genes"])
    F, G = out["F"], out["G"]
    N, T = ref["epsilon"].shape
    unreach = ref["tflag_no_cut"] | ref["tflag_epsilon_tip"]  # SPEC §5.4 deviation
    rec_ok = ~unreach.any(axis=1)
    tgt_ok = np.repeat(rec_ok[:, None], T, axis=1)
    g8bug = ref["tflag_g8_original_vector_bug"]
    Gt = G.reshape(N, T, 9)
    mine_terms = np.concatenate([np.ceil(Gt[..., :5]), Gt[..., 5:8]], axis=-1)
    res = {
        "IK": _rate(np.abs(F[:, 0] - ref["ik_raw"]) <= IK_TOL, rec_ok),
        "LtS": _rate(F[:, 1] == ref["lts"], rec_ok),
        "UND": _rate(F[:, 2] == ref["und"], rec_ok),
        "LoS": _rate(F[:, 3] == ref["los"], rec_ok),
        "LEN": _rate(np.abs(F[:, 4] - ref["length"]) <= LEN_TOL, rec_ok),
        "penalty": _rate(np.abs(out["sgr_penalty"] - ref["penalty"]) < 1e-6,
                         rec_ok & ~g8bug.any(axis=1)),
        "feasible": _rate((out["sgr_penalty"] == 0) == (ref["penalty"] == 0),
                          rec_ok & ~g8bug.any(axis=1)),
        "eps": _rate(out["sgr_eps"] == ref["epsilon"], tgt_ok),
        "n_bar": _rate(out["sgr_n_bar"] == ref["last_index"], tgt_ok),
        "l_cut": _rate(np.abs(out["sgr_l_cut"] - ref["cut_length"]) <= LEN_TOL, tgt_ok),
        "theta_x": _rate(np.abs(out["sgr_theta_eps"][..., 0] - ref["final_angle_x"])
                         <= THETA_TOL, tgt_ok),
        "theta_y": _rate(np.abs(out["sgr_theta_eps"][..., 1] - ref["final_angle_y"])
                         <= THETA_TOL, tgt_ok),
    }
    for k in range(8):
        mask = tgt_ok & ~g8bug if k == 7 else tgt_ok
        res[f"g{k + 1}"] = _rate(mine_terms[..., k] == ref["g"][..., k], mask)
    # where the original's g8 has its vector bug, ours must still be a 0/1 flag
    res["g8_flagged_is_flag"] = _rate(np.isin(mine_terms[..., 7], (0.0, 1.0)), tgt_ok & g8bug)
    return res


def compare_stored(problem: SGRProblem, ref: dict[str, np.ndarray]) -> dict[str, tuple]:
    """Agreement with the stored best designs of the authors' study runs."""
    out = evaluate_genes(problem, ref["genes"])
    F = out["F"]
    extra = ref["extra"]
    n = problem.n_links
    eps_ref = extra[:, 0:-1:2, 0]
    nbar_ref = extra[:, 0:-1:2, 2]
    unreach = (nbar_ref == 0) | (eps_ref == n + 1)  # SPEC §5.4 deviation
    rec_ok = ~unreach.any(axis=1)
    tgt_ok = np.repeat(rec_ok[:, None], eps_ref.shape[1], axis=1)
    return {
        "IK": _rate(np.abs(F[:, 0] - ref["ik_raw"]) <= IK_TOL, rec_ok),
        "LtS": _rate(F[:, 1] == ref["lts"], rec_ok),
        "UND": _rate(F[:, 2] == ref["und"], rec_ok),
        "LoS": _rate(F[:, 3] == ref["los"], rec_ok),
        "LEN": _rate(np.abs(F[:, 4] - ref["length"]) <= LEN_TOL, rec_ok),
        "penalty": _rate(np.abs(out["sgr_penalty"] - ref["penalty"]) < 1e-6, rec_ok),
        "feasible": _rate((out["sgr_penalty"] == 0) == (ref["penalty"] == 0), rec_ok),
        "eps": _rate(out["sgr_eps"] == eps_ref, tgt_ok),
        "n_bar": _rate(out["sgr_n_bar"] == nbar_ref, tgt_ok),
        "l_cut": _rate(np.abs(out["sgr_l_cut"] - extra[:, 0:-1:2, 3]) <= LEN_TOL, tgt_ok),
        "theta_x": _rate(np.abs(out["sgr_theta_eps"][..., 0] - extra[:, 0:-1:2, 1])
                         <= THETA_TOL, tgt_ok),
        "theta_y": _rate(np.abs(out["sgr_theta_eps"][..., 1] - extra[:, 1::2, 1])
                         <= THETA_TOL, tgt_ok),
    }


def min_rate(field: str) -> float:
    """The agreement the issue asks for: 98 % for the fp-fragile UND, else 99.5 %."""
    return 0.98 if field == "UND" else 0.995
