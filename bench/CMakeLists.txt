# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.
