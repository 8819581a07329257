# One executable per examples/<name>.cpp. Targets are prefixed to stay clear of
# other target names (and reserved ones such as "test"); the binary keeps the
# plain <name>.
file(GLOB floe_example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")

foreach(source IN LISTS floe_example_sources)
  get_filename_component(name "${source}" NAME_WLE)
  add_executable(floe_example_${name} "${source}")
  target_link_libraries(floe_example_${name} PRIVATE floe::floe floe_warnings floe_dev_openmp floe_dev_simd)
  set_target_properties(floe_example_${name} PROPERTIES
    OUTPUT_NAME "${name}"
    RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples")
endforeach()

# The lab tests and ice_structure run over MPI ranks where floe::mpi is built
# (`mpirun -np N three_point_bending ...`, docs/parallel.md); without mpirun each is a one-rank
# run, as without MPI.
if(FLOE_MPI)
  foreach(name three_point_bending uniaxial_compression ice_structure granular_box)
    if(TARGET floe_example_${name})
      target_link_libraries(floe_example_${name} PRIVATE floe::mpi)
      target_compile_definitions(floe_example_${name} PRIVATE FLOE_EXAMPLE_MPI=1)
    endif()
  endforeach()
endif()

find_package(Threads REQUIRED)
# nlohmann_json reads the specimen examples' --config files (common/config_file.hpp); floe::floe
# itself does not depend on it.
find_package(nlohmann_json 3 REQUIRED)
foreach(source IN LISTS floe_example_sources)
  get_filename_component(name "${source}" NAME_WLE)
  target_link_libraries(floe_example_${name} PRIVATE Threads::Threads nlohmann_json::nlohmann_json)
endforeach()

# Bad input ends with one "error: ..." line and exit code 2 (DESIGN section 8).
if(FLOE_BUILD_TESTS AND TARGET floe_example_three_point_bending AND TARGET floe_example_uniaxial_compression)
  # name|arg,arg,...
  set(floe_bad_inputs
    "unknown_option|--frobnicate,1"
    "missing_value|--d"
    "negative_size|--d,-0.01"
    "zero_size|--d,0"
    "nan_size|--d,nan"
    "nan_modulus|--E-b,nan"
    "negative_modulus|--E-b,-1e9"
    "zero_strength|--sigma-b,0"
    "infinite_speed|--speed,inf"
    "unstable_dt|--dt,1e-4"
    "bad_dim|--dim,4"
    "not_a_number|--sigma-b,1MPa"
    "stray_argument|beam"
    "bad_packing|--packing,bcc"
    "fractional_threads|--threads,1.5"
    "negative_threads|--threads,-1"
    "local_damping_one|--local-damping,1"
    "negative_dt_factor|--dt,auto,--dt-factor,-0.5"
    "zero_every|--every,0"
    "fractional_every|--every,1.5"
    "missing_restart|--restart,no-such.ckpt")
  foreach(example three_point_bending uniaxial_compression)
    foreach(case IN LISTS floe_bad_inputs)
      string(FIND "${case}" "|" bar)
      string(SUBSTRING "${case}" 0 ${bar} what)
      math(EXPR from "${bar} + 1")
      string(SUBSTRING "${case}" ${from} -1 args)
      add_test(NAME example.${example}.${what}
        COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_${example}>" "-DARGS=${args}" -DEXPECT=2
                -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
      set_tests_properties(example.${example}.${what} PROPERTIES LABELS examples)
    endforeach()
    # built without floe::mpi but started as one of several MPI ranks (the launcher's
    # environment): one error line, exit 2 (with floe::mpi: example.*.mpi below)
    if(NOT FLOE_MPI)
      add_test(NAME example.${example}.under_mpirun
        COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_${example}>" "-DARGS=--d,0.02" -DEXPECT=2
                "-DMATCH=was built without floe::mpi"
                -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
      set_tests_properties(example.${example}.under_mpirun PROPERTIES LABELS examples
        ENVIRONMENT "OMPI_COMM_WORLD_SIZE=2;OMPI_COMM_WORLD_RANK=0")
    endif()
  endforeach()
  # bad input whose error names its cause: name|examples|args|text the error line must hold
  set(floe_named_refusals
    "scene_too_big|both|--d,1e-5|this machine has"
    "long_specimen|both|--length,1e6|this machine has"
    "huge_3d|both|--dim,3,--d,0.0005|particles per GB"
    "fast_drive|both|--speed,1e6|faster than the step resolves"
    "thin_specimen|both|--height,0.015|under 2 particle diameters"
    "negative_max_time|both|--max-time,-1|--max-time must be positive"
    "bad_max_travel|both|--max-travel,far|--max-travel must be a finite number"
    "tiny_tool|three_point_bending|--tool-radius,1e-9|at least 0.0025 m"
    "span_past_ends|three_point_bending|--span,0.69|at most 0.68 m"
    "short_span|three_point_bending|--span,0.1|under twice the beam height"
    "utf16_config|three_point_bending|--config,${PROJECT_SOURCE_DIR}/tests/examples/configs/utf16.json|is UTF-16")
  foreach(case IN LISTS floe_named_refusals)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 what)
    list(GET parts 1 which)
    list(GET parts 2 args)
    list(GET parts 3 match)
    set(examples three_point_bending uniaxial_compression)
    if(NOT which STREQUAL "both")
      set(examples ${which})
    endif()
    foreach(example IN LISTS examples)
      add_test(NAME example.${example}.${what}
        COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_${example}>" "-DARGS=${args}" -DEXPECT=2
                "-DMATCH=${match}" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
      set_tests_properties(example.${example}.${what} PROPERTIES LABELS examples)
    endforeach()
  endforeach()
  # a run that ends at its limit before the specimen fails: exit code 4, a lower bound of the
  # strength and no strength (name|example|args|stdout must hold|stdout must not hold, '|'-separated as OUT_NOT)
  set(floe_no_failure
    "no_failure_time|three_point_bending|--speed,0.02,--max-time,0.05|no failure within --max-time 0.05 s|sigma_f =#first at t = -1#E_s ="
    "no_failure_travel|uniaxial_compression|--speed,0.2,--max-travel,0.0005|no failure within --max-travel 0.0005 m|sigma_c =#E_s ="
    "no_failure_json|three_point_bending|--speed,0.02,--max-time,0.05,--json|\"sigma_f\": null|\"sigma_f\": 0")
  foreach(case IN LISTS floe_no_failure)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 what)
    list(GET parts 1 example)
    list(GET parts 2 args)
    list(GET parts 3 match)
    list(GET parts 4 unwanted)
    string(REPLACE "#" "|" unwanted "${unwanted}")
    add_test(NAME example.${example}.${what}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_${example}>" "-DARGS=${args},--quiet" -DEXPECT=4
              "-DOUT_MATCH=${match}" "-DOUT_NOT=${unwanted}" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.${example}.${what} PROPERTIES LABELS examples)
  endforeach()
  # a failed run whose curve gives no E_s says why: here the sampling is coarser than the test
  add_test(NAME example.three_point_bending.coarse_sampling
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_three_point_bending>"
            "-DARGS=--d,0.02,--speed,0.2,--sample,0.005,--quiet" -DEXPECT=3 "-DMATCH=is too coarse"
            -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(example.three_point_bending.coarse_sampling PROPERTIES LABELS examples)
  # a checkpoint of one example is refused by the other, naming both
  add_test(NAME example.foreign_checkpoint
    COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/foreign_checkpoint.sh" "$<TARGET_FILE:floe_example_three_point_bending>"
            "$<TARGET_FILE:floe_example_uniaxial_compression>" "${CMAKE_CURRENT_BINARY_DIR}/foreign_checkpoint")
  set_tests_properties(example.foreign_checkpoint PROPERTIES LABELS examples TIMEOUT 120)
  # far above the stable step, forced: the run fails (the guard trips, or the specimen breaks
  # before a curve could be measured): exit 3, one error line, the curve so far written
  foreach(example three_point_bending uniaxial_compression)
    set(curve "${CMAKE_CURRENT_BINARY_DIR}/guard_${example}.csv")
    add_test(NAME example.${example}.unstable_run
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_${example}>"
              "-DARGS=--d,0.02,--dt,1e-4,--force-dt,--quiet,--csv,${curve}" -DEXPECT=3 "-DFILE=${curve}"
              -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.${example}.unstable_run PROPERTIES LABELS "examples;stability")
  endforeach()
  # --config files with bad content: one error line naming the file, exit 2
  set(configs "${PROJECT_SOURCE_DIR}/tests/examples/configs")
  foreach(case "unknown_key|unknown option --bogus" "invalid|invalid.json" "array_value|array_value.json"
               "negative_d|--d must be positive")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 what)
    list(GET parts 1 match)
    add_test(NAME example.three_point_bending.config_${what}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_three_point_bending>"
              "-DARGS=--config,${configs}/${what}.json" -DEXPECT=2 "-DMATCH=${match}"
              -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.three_point_bending.config_${what} PROPERTIES LABELS examples)
  endforeach()
  # the shipped example configs parse (--help then lists the options with the file's values)
  foreach(case "three_point_bending|bending_d5" "uniaxial_compression|compression_fast")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 example)
    list(GET parts 1 file)
    add_test(NAME example.${example}.config_${file}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_${example}>"
              "-DARGS=--config,${CMAKE_CURRENT_SOURCE_DIR}/config/${file}.json,--help"
              -DEXPECT=0 -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.${example}.config_${file} PROPERTIES LABELS examples)
  endforeach()
  # stopped by a signal (exit 130) and resumed from the checkpoint: the same curve and break
  # log, byte for byte; damaged checkpoints refused with exit 2
  foreach(case "three_point_bending|INT|0.02" "uniaxial_compression|TERM|0.1")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 example)
    list(GET parts 1 signal)
    list(GET parts 2 speed)
    add_test(NAME example.${example}.restart_after_sig${signal}
      COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/restart.sh" "$<TARGET_FILE:floe_example_${example}>"
              "${CMAKE_CURRENT_BINARY_DIR}/restart_${example}" ${signal} --d 0.01 --speed ${speed})
    set_tests_properties(example.${example}.restart_after_sig${signal} PROPERTIES LABELS examples TIMEOUT 300)
  endforeach()
  # the adaptive drive moving the top platen (a field::walls wall whose velocity it changes),
  # stopped in its first ramp: the walls' and the drive's state come back with every bit
  add_test(NAME example.uniaxial_compression.restart_platen_adaptive
    COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/restart.sh" "$<TARGET_FILE:floe_example_uniaxial_compression>"
            "${CMAKE_CURRENT_BINARY_DIR}/restart_platen_adaptive" INT --d 0.025 --plates platen --drive adaptive)
  set_tests_properties(example.uniaxial_compression.restart_platen_adaptive PROPERTIES LABELS examples TIMEOUT 300)
  foreach(case "restitution|0|--e,0.5" "bad_restitution|2|--e,1.5" "unknown_option|2|--x,1")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 what)
    list(GET parts 1 code)
    list(GET parts 2 args)
    add_test(NAME example.collision.${what}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_collision>" "-DARGS=${args}" -DEXPECT=${code}
              -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.collision.${what} PROPERTIES LABELS examples)
  endforeach()
  # ice_structure: bad input (one error line naming the cause, exit 2), a run that never
  # reaches the structure (exit 4, no load printed), and a short run that loads it
  foreach(case "angle_90|--angle,90|--angle must be in (0, 90)" "angle_zero|--angle,0|--angle must be positive"
               "ice_sinks|--rho-i,1030|would not float" "one_row|--d,0.4|under 2 particle rows"
               "negative_speed|--speed,-0.1|--speed must be positive" "negative_drag|--drag-heave,-1|--drag-heave must not be negative"
               "structure_inside|--gap,-0.05|--gap must not be negative" "bad_dim|--dim,1|--dim must be 2 or 3"
               "unknown_option|--bogus,1|unknown option --bogus" "nan_thickness|--h-ice,nan|--h-ice must be a finite number"
               "sheet_too_big|--length,1e7|this machine has" "tiny_particles|--d,1e-5|this machine has"
               "short_time_limit|--max-time,0.001|--sample is longer than --max-time"
               "missing_restart|--restart,no-such.ckpt|cannot read checkpoint no-such.ckpt"
               "unwritable_png|--png,${PROJECT_SOURCE_DIR}/README.md/png|--png: cannot create the directory"
               "unwritable_vtk|--vtk,${PROJECT_SOURCE_DIR}/README.md/vtk|--vtk: cannot create the directory"
               "unwritable_checkpoint|--checkpoint,${PROJECT_SOURCE_DIR}/README.md/run.ckpt|is not a directory"
               "zero_every|--every,0|--every must be at least 1"
               "config_unknown_key|--config,${PROJECT_SOURCE_DIR}/tests/examples/configs/unknown_key.json|unknown option --bogus"
               "config_invalid|--config,${PROJECT_SOURCE_DIR}/tests/examples/configs/invalid.json|is not valid JSON"
               "locked_face|--angle,60,--mu-structure,0.6|locks the face"
               "bad_structure|--structure,pyramid|--structure must be slope or cone"
               "cone_in_2d|--structure,cone|--structure cone needs --dim 3"
               "cone_wider_than_sheet|--structure,cone,--dim,3,--width,1,--cone-diameter,2|is not wider than --cone-diameter"
               "bad_precision|--precision,half|--precision must be double or float")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 what)
    list(GET parts 1 args)
    list(GET parts 2 match)
    add_test(NAME example.ice_structure.${what}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>" "-DARGS=${args}" -DEXPECT=2
              "-DMATCH=${match}" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.ice_structure.${what} PROPERTIES LABELS examples)
  endforeach()
  add_test(NAME example.ice_structure.never_reached
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>"
            "-DARGS=--length,5,--gap,1,--speed,0.1,--max-time,0.05,--quiet" -DEXPECT=4 "-DMATCH=did not reach the structure"
            "-DOUT_NOT=peak" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(example.ice_structure.never_reached PROPERTIES LABELS examples)
  add_test(NAME example.ice_structure.short_run
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>"
            "-DARGS=--length,8,--max-time,0.3,--json,--quiet" -DEXPECT=0 "-DOUT_MATCH=\"peak_Fx\": " "-DOUT_NOT=\"peak_Fx\": 0,"
            -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(example.ice_structure.short_run PROPERTIES LABELS examples)
  # a 3D sheet against a cone (its whole load in N); about 6 s in Release and minutes under the
  # sanitizers, so labelled validation, which the asan preset leaves out
  add_test(NAME example.ice_structure.cone_run
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>"
            "-DARGS=--dim,3,--structure,cone,--length,1.5,--width,1.5,--cone-diameter,0.75,--max-time,0.2,--threads,1,--json,--quiet"
            -DEXPECT=0 "-DOUT_MATCH=\"load_unit\": \"N\"" "-DOUT_NOT=\"peak_Fx\": 0,|\"peak_Fx\": null"
            -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(example.ice_structure.cone_run PROPERTIES LABELS "examples;validation" TIMEOUT 900)
  # float: the slope's step at 0.5 m/s is under 100 coordinate spacings of float 8 m out
  add_test(NAME example.ice_structure.float_refused
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>"
            "-DARGS=--precision,float,--length,8,--max-time,0.3,--threads,1,--quiet" -DEXPECT=2
            "-DMATCH=under 100 coordinate spacings of float" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(example.ice_structure.float_refused PROPERTIES LABELS examples)
  # --png without gnuplot: one error line before the run
  add_test(NAME example.ice_structure.png_without_gnuplot
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>"
            "-DARGS=--length,8,--max-time,0.1,--png,${CMAKE_CURRENT_BINARY_DIR}/ice_no_gnuplot" -DEXPECT=2
            "-DMATCH=--png: gnuplot not found" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(example.ice_structure.png_without_gnuplot PROPERTIES LABELS examples
    ENVIRONMENT "FLOE_GNUPLOT=/nonexistent/gnuplot")
  # a run to 0.3 s resumed from its checkpoint to 0.6 s: the numbers, load record and break log
  # of one run to 0.6 s; --config; foreign and damaged checkpoints refused
  add_test(NAME example.ice_structure.restart
    COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/ice_restart.sh" "$<TARGET_FILE:floe_example_ice_structure>"
            "$<TARGET_FILE:floe_example_three_point_bending>" "${CMAKE_CURRENT_BINARY_DIR}/ice_restart")
  set_tests_properties(example.ice_structure.restart PROPERTIES LABELS examples TIMEOUT 300)
  # stopped by SIGINT before the first crack (exit 130) and resumed: the same load record and
  # break log, byte for byte (the specimen examples' test; the time limit is given anew)
  add_test(NAME example.ice_structure.restart_after_sigINT
    COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/restart.sh" "$<TARGET_FILE:floe_example_ice_structure>"
            "${CMAKE_CURRENT_BINARY_DIR}/restart_ice_structure" INT --length 8 --max-time 0.7)
  set_tests_properties(example.ice_structure.restart_after_sigINT PROPERTIES LABELS examples TIMEOUT 300
    ENVIRONMENT "RESUME_OPTIONS=--max-time 0.7")
  # over MPI ranks: the numbers, load record and break log of one process on 2 and 3 ranks, a
  # checkpoint written on 2 ranks resumed on 3 and in one process (docs/parallel.md)
  if(FLOE_MPI)
    set(floe_ice_mpi_flags ${MPIEXEC_PREFLAGS})
    execute_process(COMMAND "${MPIEXEC_EXECUTABLE}" --version OUTPUT_VARIABLE floe_ice_mpiexec_version
                    ERROR_VARIABLE floe_ice_mpiexec_version RESULT_VARIABLE floe_ice_mpiexec_result)
    if(floe_ice_mpiexec_result EQUAL 0 AND floe_ice_mpiexec_version MATCHES "Open MPI|OpenRTE")
      list(APPEND floe_ice_mpi_flags --oversubscribe)
    endif()
    add_test(NAME example.ice_structure.mpi
      COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/ice_mpi.sh" "${MPIEXEC_EXECUTABLE}"
              "$<TARGET_FILE:floe_example_ice_structure>" "${CMAKE_CURRENT_BINARY_DIR}/ice_mpi" ${floe_ice_mpi_flags})
    set_tests_properties(example.ice_structure.mpi PROPERTIES LABELS "examples;mpi" TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_mpi_yield_when_idle=1")
    # the lab tests over MPI ranks: one process's numbers (the ledger's to 1e-6), load curve and
    # break log on 2 and 3 ranks, a checkpoint written on 2 ranks resumed on 3 and in one process;
    # the bending beam at d = 20 mm, the compression block between platens at d = 20 mm, both
    # loaded at 20 mm/s
    foreach(case "three_point_bending|--d,0.02,--speed,0.02" "uniaxial_compression|--d,0.02,--plates,platen,--speed,0.02")
      string(REPLACE "|" ";" parts "${case}")
      list(GET parts 0 example)
      list(GET parts 1 args)
      string(REPLACE "," ";" args "${args}")
      add_test(NAME example.${example}.mpi
        COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/specimen_mpi.sh" "${MPIEXEC_EXECUTABLE}"
                "$<TARGET_FILE:floe_example_${example}>" "${CMAKE_CURRENT_BINARY_DIR}/${example}_mpi"
                ${floe_ice_mpi_flags} -- ${args})
      set_tests_properties(example.${example}.mpi PROPERTIES LABELS "examples;mpi" TIMEOUT 300
        ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_mpi_yield_when_idle=1")
    endforeach()
    # the granular collapse: one process's JSON on 2 and 3 ranks
    add_test(NAME example.granular_box.mpi
      COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/json_mpi.sh" "${MPIEXEC_EXECUTABLE}"
              "$<TARGET_FILE:floe_example_granular_box>" "${CMAKE_CURRENT_BINARY_DIR}/granular_box_mpi"
              ${floe_ice_mpi_flags} --)
    set_tests_properties(example.granular_box.mpi PROPERTIES LABELS "examples;mpi" TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_mpi_yield_when_idle=1")
  endif()
  # --vtk and --png (the pictures where gnuplot is found) write their files; a resumed series
  # goes on with the same last frame
  find_program(FLOE_GNUPLOT_EXECUTABLE gnuplot)
  set(ice_pictures "")
  set(ice_gnuplot "")
  if(FLOE_GNUPLOT_EXECUTABLE)
    set(ice_pictures png)
    set(ice_gnuplot "FLOE_GNUPLOT=${FLOE_GNUPLOT_EXECUTABLE}")
  else()
    message(STATUS "floe: gnuplot not found; example.ice_structure.outputs checks the VTK files only")
  endif()
  add_test(NAME example.ice_structure.outputs
    COMMAND "${PROJECT_SOURCE_DIR}/tests/examples/ice_outputs.sh" "$<TARGET_FILE:floe_example_ice_structure>"
            "${CMAKE_CURRENT_BINARY_DIR}/ice_outputs" ${ice_pictures})
  set_tests_properties(example.ice_structure.outputs PROPERTIES LABELS examples TIMEOUT 300
    ENVIRONMENT "${ice_gnuplot}")
  # V3 (docs/ice-structure.md): a slow drive against 45 and 60 degree slopes, through the first
  # breaking cycle: the peak load near Croasdale's H_B and the first breaking length near
  # pi / (4 beta) (measured: 1.09 and 1.00 at 45 degrees on this sheet), in a stated band
  foreach(angle 45 60)
    add_test(NAME example.ice_structure.v3_band_${angle}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_ice_structure>"
              "-DARGS=--angle,${angle},--speed,0.1,--length,20,--max-time,3,--json,--quiet"
              "-DBANDS=peak_over_H_B:0.7:1.5,first_breaking_length:4.5:10"
              -P "${PROJECT_SOURCE_DIR}/tests/examples/json_band.cmake")
    set_tests_properties(example.ice_structure.v3_band_${angle} PROPERTIES LABELS "examples;validation" TIMEOUT 600)
  endforeach()
endif()

# The granular collapse (examples/granular_box.cpp, docs/granular.md): the pile at rest carries
# its weight on the walls (statics, to 1e-3), its run-out lies within 25 % of the scaling of
# Lube et al. (2005) at a = 3.7 (measured: 4.32 against 4.55), and bad input is refused.
if(FLOE_BUILD_TESTS AND TARGET floe_example_granular_box)
  add_test(NAME example.granular_box.band
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_granular_box>" "-DARGS=--json,--quiet"
            "-DBANDS=walls_load_over_weight:0.999:1.001,kinetic_over_potential_drop:0:1e-6,runout:3.41:5.69"
            -P "${PROJECT_SOURCE_DIR}/tests/examples/json_band.cmake")
  set_tests_properties(example.granular_box.band PROPERTIES LABELS "examples;validation")
  foreach(case "negative_d|--d,-1|2" "bad_dim|--dim,4|2" "no_room|--width,0.1|2" "fractional_count|--across,1.5|2"
               "too_many_steps|--d,1e-9|2" "unknown_option|--frob,1|2" "not_settled|--max-time,0.01|4")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 what)
    list(GET parts 1 args)
    list(GET parts 2 code)
    add_test(NAME example.granular_box.${what}
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_granular_box>" "-DARGS=${args},--quiet"
              -DEXPECT=${code} -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(example.granular_box.${what} PROPERTIES LABELS examples)
  endforeach()
endif()
