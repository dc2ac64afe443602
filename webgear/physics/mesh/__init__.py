"""Gear mesh of one helical half: geometry, loaded tooth contact analysis, mesh stiffness.

geometry       involute helical geometry, plane of action, contact lines, geometry checks
contact_lines  contact lines cut into points at each mesh position
tooth          tooth compliance: potential-energy beam, fillet foundation, Hertz, face coupling
separations    initial separations from tip relief, crowning and lead slope
contact        the Conry-Seireg contact problem (active set and cvxpy)
ltca           the LTCA of one half over a mesh period (Eq. 13 stiffness, transmission error)
fourier        Fourier series of sampled periodic curves (Eq. 14)
stiffness      MeshStiffness / HerringboneMesh records, ``mesh_excitation(design)`` (cached)
iso6336        ISO 6336-1 method B single and mesh stiffness
"""
