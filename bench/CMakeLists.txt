# Benchmarks are added by the bounds and checker issues.
