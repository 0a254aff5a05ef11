# coupling/: FE faces as DEM wall facets, DEM forces as FE loads (issue
# "Coupling layer"). Nothing is built here yet.
