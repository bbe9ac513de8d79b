# The layering check: no file of a module includes a header of a module it does not link.
#
# parkbench_add_module records each module's direct parkbench dependencies; at the end of the
# configure, parkbench_check_module_includes() takes the transitive closure and reads every
# src/<module>/*.cpp and include/parkbench/<module>/**.hpp. An include of parkbench/<other>/ where
# <other> is outside the closure fails the configure, naming the file, the line and the module.
# A header-only include would compile and link today and break the day the header gains a .cpp,
# so it is caught here rather than by the linker.

function(parkbench_module_closure module out)
  set(done "")
  set(todo ${module})
  while(todo)
    list(POP_FRONT todo current)
    if(current IN_LIST done)
      continue()
    endif()
    list(APPEND done ${current})
    get_property(deps GLOBAL PROPERTY PARKBENCH_DEPS_${current})
    list(APPEND todo ${deps})
  endwhile()
  set(${out} ${done} PARENT_SCOPE)
endfunction()

# Checks `files` (absolute paths) against the closure of the modules in `linked`.
function(parkbench_check_includes what files linked)
  set(allowed "")
  foreach(m ${linked})
    parkbench_module_closure(${m} closure)
    list(APPEND allowed ${closure})
  endforeach()
  set(errors "")
  foreach(file ${files})
    file(STRINGS ${file} lines REGEX "^#include \"parkbench/[a-z_]+/")
    foreach(line ${lines})
      string(REGEX MATCH "parkbench/([a-z_]+)/" _ "${line}")
      set(included ${CMAKE_MATCH_1})
      if(NOT included IN_LIST allowed)
        file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${file})
        string(APPEND errors "\n  ${rel}: ${line} (module '${included}' is not linked by ${what})")
      endif()
    endforeach()
  endforeach()
  if(errors)
    message(FATAL_ERROR "parkbench: layering broken:${errors}\n"
            "Link the module in parkbench_add_module(), or move the code to where it belongs.")
  endif()
endfunction()

function(parkbench_check_module_includes)
  get_property(modules GLOBAL PROPERTY PARKBENCH_MODULE_NAMES)
  foreach(module ${modules})
    file(GLOB_RECURSE files ${PROJECT_SOURCE_DIR}/src/${module}/*.cpp
         ${PROJECT_SOURCE_DIR}/include/parkbench/${module}/*.hpp)
    parkbench_check_includes("module '${module}'" "${files}" ${module})
  endforeach()
endfunction()
