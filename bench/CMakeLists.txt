# Benchmarks (each runs its peer in the same process) land with the issues that set
# performance targets (render: issue 3, edge: issue 4, closedloop: issue 5).
