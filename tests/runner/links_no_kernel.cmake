# ctest RunnerLinksNoKernel: dem-sweep links the contract, not the kernel. A kernel in the
# binary shows as OpenMP's runtime among its shared libraries (ldd) or as the kernel's own
# symbols (nm); dem-run, which does link the kernel, must be caught by the same checks, so
# the test shows it can fail.
#   cmake -DRUNNER=<dem-sweep> -DKERNEL=<dem-run> -P links_no_kernel.cmake
set(kernel_symbols "gransweep::System::|gransweep::NeighborList::|gransweep::estimate_stable_step|gransweep::check_run_plan|gransweep::load_scene_text|gransweep::run_shear_scene")

# The kernel's traces in `binary`, as a list of what was found (empty: none).
function(kernel_traces out binary)
  execute_process(COMMAND ldd ${binary} OUTPUT_VARIABLE libraries RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ldd ${binary} failed (${rc})")
  endif()
  execute_process(COMMAND nm -C --defined-only ${binary} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm ${binary} failed (${rc})")
  endif()
  set(found "")
  string(REGEX MATCH "lib[a-z]*omp[^ ]*" omp "${libraries}")
  if(omp)
    list(APPEND found "links ${omp}")
  endif()
  string(REGEX MATCH "(${kernel_symbols})[^\n]*" symbol "${symbols}")
  if(symbol)
    list(APPEND found "defines ${symbol}")
  endif()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

kernel_traces(in_runner ${RUNNER})
if(in_runner)
  message(FATAL_ERROR "${RUNNER} holds the kernel: ${in_runner}")
endif()
kernel_traces(in_kernel ${KERNEL})
list(LENGTH in_kernel count)
if(NOT count EQUAL 2)
  message(FATAL_ERROR "the check misses the kernel in ${KERNEL} (found only: ${in_kernel})")
endif()
message(STATUS "${RUNNER}: no OpenMP runtime, no kernel symbol; ${KERNEL}: ${in_kernel}")
