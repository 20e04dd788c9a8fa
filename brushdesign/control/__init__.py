"""Controllers of a design: Stewart kinematics, inverse speed map, differential drive,
MPC/QP on OSQP (with cvxpy twins), the paper's point tracking, closed-loop simulation."""
