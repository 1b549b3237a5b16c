# cmake -DSUSPD=... -DSRC=... -DOUT=... [-DPYTHON=python3 with matplotlib] -P report_sim_run.cmake
# `suspd run --backend sim --arm smc-ndob --duration 3 --record FILE`, then
# `suspd report FILE --json`: exactly one smc-ndob segment, every metric a finite number.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(rec ${OUT}/run.rec)
execute_process(
  COMMAND ${SUSPD} run --config ${SRC}/config/sim.yaml --backend sim --arm smc-ndob --duration 3 --record ${rec}
          --set socket.path=${OUT}/suspd.sock --set recording.dir=${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE run_out ERROR_VARIABLE run_err TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "suspd run exited ${rc}:\n${run_out}\n${run_err}")
endif()

execute_process(COMMAND ${SUSPD} report ${rec} --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "suspd report exited ${rc}:\n${json}\n${err}")
endif()
string(JSON nrec LENGTH "${json}" recordings)
string(JSON nseg LENGTH "${json}" recordings 0 segments)
if(NOT nrec EQUAL 1 OR NOT nseg EQUAL 1)
  message(FATAL_ERROR "expected 1 recording with 1 segment, got ${nrec} and ${nseg}:\n${json}")
endif()
string(JSON ctrl GET "${json}" recordings 0 segments 0 controller)
if(NOT ctrl STREQUAL "smc-ndob")
  message(FATAL_ERROR "the segment's controller is ${ctrl}, not smc-ndob")
endif()
string(JSON weighting GET "${json}" recordings 0 weighting)
if(NOT weighting MATCHES "^(iso2631-wk|iso2631-wd|paper-eq46)$")
  message(FATAL_ERROR "weighting ${weighting}")
endif()
foreach(key t0 t1 rms_acc rms_acc_w crest_factor mtvv vdv peak_acc peak_x1 peak_rsd peak_rtf)
  string(JSON type TYPE "${json}" recordings 0 segments 0 ${key})
  string(JSON value GET "${json}" recordings 0 segments 0 ${key})
  # nlohmann writes a non-finite double as null, so NUMBER means finite.
  if(NOT type STREQUAL "NUMBER")
    message(FATAL_ERROR "${key} is ${type} (${value}), not a finite number:\n${json}")
  endif()
  message(STATUS "${key} = ${value}")
endforeach()
string(JSON t0 GET "${json}" recordings 0 segments 0 t0)
string(JSON t1 GET "${json}" recordings 0 segments 0 t1)
if(t1 LESS_EQUAL t0)
  message(FATAL_ERROR "t1 ${t1} <= t0 ${t0}")
endif()

# The table prints too.
execute_process(COMMAND ${SUSPD} report ${rec} RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT table MATCHES "smc-ndob" OR NOT table MATCHES "rms_acc_w")
  message(FATAL_ERROR "suspd report (table) exited ${rc}:\n${table}\n${err}")
endif()
message(STATUS "\n${table}")

# The figure, when Debian's python3 has matplotlib.
set(has_mpl 1)
if(PYTHON)
  execute_process(COMMAND ${PYTHON} -c "import matplotlib" RESULT_VARIABLE has_mpl OUTPUT_QUIET ERROR_QUIET)
endif()
if(has_mpl EQUAL 0)
  set(ENV{SUSPD_PYTHON} ${PYTHON})
  execute_process(COMMAND ${SUSPD} report ${rec} --png ${OUT}/run.png RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "suspd report --png exited ${rc}: ${err}")
  endif()
  file(READ ${OUT}/run.png magic LIMIT 8 HEX)
  if(NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${OUT}/run.png is not a PNG (${magic})")
  endif()
endif()

# A file that is no recording: exit 2.
file(WRITE ${OUT}/not.rec "not a recording\n")
execute_process(COMMAND ${SUSPD} report ${OUT}/not.rec RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "suspd report on a non-recording exited ${rc}, not 2")
endif()
