"""The C targets: generated C of the observers and detectors, and the checks of that C.

* :mod:`.observer_c`: the paper's Kalman observer and Mahalanobis detector as strict C99;
* :mod:`.scheduled_c`: the scheduled wind-estimating observer with its CUSUM;
* :mod:`.drift_c`: the slow-drift FIR from the wave preview;
* :mod:`.embedded`: the float32 libraries on a Cortex-M4F under QEMU (sizes, stack, replay);
* :mod:`.fuzz`: the libraries under ASan and UBSan, and called from C++.
"""
