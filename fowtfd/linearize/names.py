"""Names of the linear model's signals shared below and beside :mod:`.model` (one spelling)."""

__all__ = ["PAPER_OUTPUTS", "WAVE_INPUT"]

#: the paper's measured outputs (its section 3)
PAPER_OUTPUTS = ("rotor_speed", "surge", "pitch")
#: the previewed wave elevation at the platform, the excitation model's input
WAVE_INPUT = "wave_elevation_preview"
