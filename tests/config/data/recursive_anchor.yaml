# A self-referencing anchor (a cycle); must be refused, not recursed into.
mpc: &m {horizon: 30, self: *m}
