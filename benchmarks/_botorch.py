"""BoTorch's qLogNEHVI on the benchmark problems, for ``bench_mobo.py --method botorch``.

What a BoTorch user gets from its documented multi-objective loop, not a tuned variant:
one ``SingleTaskGP`` per response (objectives and constraints; BoTorch's default
kernel, priors and inferred noise, outputs standardized) on inputs scaled to the unit
cube, fitted by ``fit_gpytorch_mll``; ``qLogNoisyExpectedHypervolumeImprovement`` with
the constraints as outcome constraints (feasible where <= 0) and BoTorch's default
sampler; ``optimize_acqf`` with 10 restarts and 512 raw samples (joint optimization of
the ``q`` points of a batch). The initial designs are the driver's own (the same
maximin LHS for the same seed), so both methods start from the same data. BoTorch
maximizes: the objectives and the reference point are negated.

Needs the ``botorch`` extra (``pip install ".[botorch]"``; CPU torch is enough).
"""

import time

import numpy as np

from uas_codesign_mdao.drivers.doe import maximin_lhs
from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    bounds,
    constraint_upper,
    constraints,
    evaluate,
    num_constraints,
    num_objectives,
    true_hypervolume,
)

#: optimize_acqf settings (BoTorch's tutorials' values)
NUM_RESTARTS, RAW_SAMPLES = 10, 512


def _responses(name, X):
    """Objectives (n, m) and constraints as g <= 0 (n, c) at physical designs X."""
    F = np.array([evaluate(name, x) for x in X])
    if num_constraints(name):
        G = np.array([constraints(name, x) for x in X]) - constraint_upper(name)
    else:
        G = np.zeros((len(X), 0))
    return F, G


def _front_ratio(name, F, G):
    feasible = np.all(G <= 0, axis=1) & np.all(np.isfinite(F), axis=1)
    F = F[feasible]
    if not len(F):
        return 0.0
    return hypervolume(F[non_dominated(F)], PROBLEMS[name][1]) / true_hypervolume(name)


def run_botorch(name, seed, infill, q=1):
    """One qLogNEHVI run: the driver's DoE, then ``infill`` designs in batches of ``q``.

    Returns
    -------
    dict
        ``hv`` (feasible evaluated front / true front), ``wall`` [s], ``per_iteration``
        (mean seconds of fit + acquisition per batch), ``n`` evaluations, ``feasible``.
    """
    import torch
    from botorch.acquisition.multi_objective.logei import (
        qLogNoisyExpectedHypervolumeImprovement,
    )
    from botorch.acquisition.multi_objective.objective import (
        IdentityMCMultiOutputObjective,
    )
    from botorch.fit import fit_gpytorch_mll
    from botorch.models import ModelListGP, SingleTaskGP
    from botorch.models.transforms.outcome import Standardize
    from botorch.optim import optimize_acqf
    from gpytorch.mlls import SumMarginalLogLikelihood

    torch.manual_seed(seed)
    torch.set_num_threads(1)  # as the driver's runs (one BLAS thread each)
    lo, hi = bounds(name)
    dim, m = lo.size, num_objectives(name)
    U = maximin_lhs(11 * dim - 5, dim, seed)
    F, G = _responses(name, lo + U * (hi - lo))
    ref = -torch.tensor(PROBLEMS[name][1], dtype=torch.double)
    unit = torch.stack([torch.zeros(dim), torch.ones(dim)]).double()
    n_con = G.shape[1]
    con = [(lambda Z, j=j: Z[..., m + j]) for j in range(n_con)]
    steps, cpu = [], []
    t0 = time.perf_counter()
    while len(U) < 11 * dim - 5 + infill:
        start, start_cpu = time.perf_counter(), time.process_time()
        train_x = torch.tensor(U, dtype=torch.double)
        Y = np.column_stack([-F, G])
        models = [SingleTaskGP(train_x, torch.tensor(Y[:, [i]], dtype=torch.double),
                               outcome_transform=Standardize(m=1))
                  for i in range(Y.shape[1])]
        model = ModelListGP(*models)
        fit_gpytorch_mll(SumMarginalLogLikelihood(model.likelihood, model))
        acq = qLogNoisyExpectedHypervolumeImprovement(
            model=model, ref_point=ref, X_baseline=train_x, prune_baseline=True,
            objective=IdentityMCMultiOutputObjective(outcomes=list(range(m))),
            constraints=con or None)
        batch = min(q, 11 * dim - 5 + infill - len(U))
        cand, _ = optimize_acqf(acq, bounds=unit, q=batch, num_restarts=NUM_RESTARTS,
                                raw_samples=RAW_SAMPLES,
                                options={"batch_limit": 5, "maxiter": 200})
        steps.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
        new = np.clip(cand.detach().numpy(), 0.0, 1.0)
        F_new, G_new = _responses(name, lo + new * (hi - lo))
        U, F, G = np.vstack([U, new]), np.vstack([F, F_new]), np.vstack([G, G_new])
    return dict(hv=_front_ratio(name, F, G), wall=time.perf_counter() - t0,
                per_iteration=float(np.mean(steps)) if steps else 0.0,
                cpu_per_iteration=float(np.mean(cpu)) if cpu else 0.0, n=len(U),
                feasible=int(np.sum(np.all(G <= 0, axis=1))))
