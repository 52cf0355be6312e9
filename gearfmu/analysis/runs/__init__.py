"""Single runs: one recording pass over an FMU, time histories and stroboscopic samples, contact facts."""
