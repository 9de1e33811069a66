"""winglbm's post-processing: readers of a run's files (forces.h5, summary.json, field files)
and the scripts that draw and tabulate them. Run a script as a module from the repository
root, `/usr/bin/python3 -m postprocess.coefficients OUT/forces.h5`, or import its functions
(`from postprocess import coefficients`) with the repository root on PYTHONPATH."""
