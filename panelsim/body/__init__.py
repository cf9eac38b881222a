"""Body sections and their panelling: the seed's teardrop, NACA 4-digit sections and the Van de
Vooren airfoil (:mod:`.sections`), nodes, normals and collocation points (:mod:`.geometry`)."""
