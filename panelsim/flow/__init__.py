"""One body in the fluid: the panel kernels (:mod:`.kernels`, also ``panelsim.kernels``), the
boundary-element solve with the Kutta condition (:mod:`.bem`), pressure and loads (:mod:`.forces`),
the wake (:mod:`.wake`, :mod:`.wake_merge`), the fast wake evaluator (:mod:`.fastwake`), the one
induced-velocity path (:mod:`.velocity`) and the time step (:mod:`.simulation`)."""
