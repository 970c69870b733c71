# How the suite runs, for scripts/test.sh and scripts/quick.sh (sourced by both).
# glibc's malloc hands large blocks back to the kernel on free, so every large NumPy temporary
# faulted its pages in again: these keep them (a fifth of the suite's CPU time went to it).
export MALLOC_MMAP_THRESHOLD_=${MALLOC_MMAP_THRESHOLD_:-1073741824}
export MALLOC_TRIM_THRESHOLD_=${MALLOC_TRIM_THRESHOLD_:-4294967296}
export MALLOC_TOP_PAD_=${MALLOC_TOP_PAD_:-268435456}
# Each of the suite's hundreds of Python processes compiled shgen from source (a machine with
# PYTHONDONTWRITEBYTECODE set, as this one is, keeps no bytecode): 0.15 s a process. The
# bytecode goes to __pycache__ folders, which git ignores and the wheel leaves out.
unset PYTHONDONTWRITEBYTECODE
# OpenBLAS's threads spin while they wait for work: with more processes than cores they took
# CPU time from the tests (a tenth of the suite's).
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
# One worker per core and one more: a sixth of the suite's time is spent waiting (on a dask
# cluster, a browser, a child process), and the extra worker runs tests meanwhile. Each test
# file stays on one worker, so a module's GL, WebGPU and browser contexts and its fixtures are
# made once; files start longest first (tests/conftest.py).
PARALLEL=(-n "$(( $(nproc) + 1 ))" --dist loadfile --no-loadscope-reorder)
