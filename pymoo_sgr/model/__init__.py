"""The model: how a design is evaluated, as numba kernels over whole populations.

Kinematics (the nodes and frames of a configuration), material lost in bends, the
phenotype repair (ε, θε, n̄, l_n̄), the objectives, the geometry of obstacles and
orientation segments, the constraints, the one evaluation kernel that combines them, and
the visiting plan (the order of the targets). Nothing here knows pymoo; ``SGRProblem``
(``pymoo_sgr.problem``) wires this into pymoo's ``Problem``.

Two floors: kinematics, material_loss, objectives and ordering know no task; geometry,
constraints, phenotype, evaluate and plan read the task model (``pymoo_sgr.task``).
This ``__init__`` imports nothing.
"""
