# synth/: synthetic articulated bodies with ground truth (depends on fbm_core and fbm_io only).
