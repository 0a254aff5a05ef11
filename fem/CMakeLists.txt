# fem/: elastic bodies on deal.II with PETSc solvers (issue "Deformable walls
# and platens"). Nothing is built here yet.
