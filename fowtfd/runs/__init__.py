"""The run layer: what the studies, the campaign and the embedded replay share, above the
observers and detectors and below the C targets and the studies.

* :mod:`.signals`: a plant run read by the instruments into an observer's ``U`` and ``Y``; the
  paper's sea; healthy calibration residuals;
* :mod:`.turbulent`: the wind-estimating observer as the studies design it, one turbulent run;
* :mod:`.plants`: this process's compiled plants (one per configuration), ``config_hash``;
* :mod:`.engine`: where a study's many runs go (this process or dask workers), :mod:`.cluster`
  the dask client, :mod:`.progress` the progress lines of long runs.
"""
