"""Prescribed motion: the seed's pitch and burst-and-coast (:mod:`.kinematics`), composable
gaits (heave, pitch about any pivot, envelopes, tabulated gaits: :mod:`.gaits`) and the gait of a
case (:mod:`.case_gait`)."""
