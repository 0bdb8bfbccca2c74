# lcm_add_types(<target> FILES <a.lcm>... [JAR_NAME <name> JAR_VERSION <version>])
# Runs lcm-gen on the given .lcm files and creates:
#   <target>        an INTERFACE library whose include path holds the generated C++ headers;
#   <target>_python the generated Python package (for tests that decode without LCM);
#   <target>_java   a jar of the types (for lcm-spy), when a JDK and lcm.jar are present; installed in share/java
#                   as <target>.jar, or, with JAR_NAME and JAR_VERSION, as Debian's Java policy names a library:
#                   <name>-<version>.jar and the link <name>.jar to it.
find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)
find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java PATH_SUFFIXES lcm)

function(lcm_add_types target)
  cmake_parse_arguments(ARG "" "JAR_NAME;JAR_VERSION" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target})
  set(hpps "")
  set(pys "")
  set(javas "")
  foreach(lcm_file IN LISTS ARG_FILES)
    get_filename_component(name ${lcm_file} NAME_WE)
    list(APPEND hpps ${out}/cpp/arm/${name}.hpp)
    list(APPEND pys ${out}/python/arm/${name}.py)
    list(APPEND javas ${out}/java/arm/${name}.java)
  endforeach()
  list(TRANSFORM ARG_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE sources)

  add_custom_command(
    OUTPUT ${hpps} ${pys}
    COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-std c++11 --cpp-hpath ${out}/cpp ${sources}
    COMMAND ${LCM_GEN_EXECUTABLE} --python --ppath ${out}/python ${sources}
    DEPENDS ${sources}
    COMMENT "lcm-gen: C++ and Python types for ${target}"
    VERBATIM)
  add_custom_target(${target}_generated ALL DEPENDS ${hpps} ${pys})

  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_generated)
  target_include_directories(${target} SYSTEM INTERFACE $<BUILD_INTERFACE:${out}/cpp>)
  set(${target}_PYTHON_DIR ${out}/python PARENT_SCOPE)

  if(Java_FOUND AND LCM_JAR)
    set(jar ${out}/${target}.jar)
    add_custom_command(
      OUTPUT ${jar}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${out}/java ${out}/classes
      COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${out}/java ${sources}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out}/classes
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${out}/classes ${javas}
      COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${out}/classes .
      DEPENDS ${sources}
      COMMENT "lcm-gen: Java jar of ${target} for lcm-spy"
      VERBATIM)
    add_custom_target(${target}_jar ALL DEPENDS ${jar})
    # share/java: where tools/lcm-spy.sh, installed in bin/, looks.
    if(ARG_JAR_NAME)
      set(versioned ${ARG_JAR_NAME}-${ARG_JAR_VERSION}.jar)
      file(MAKE_DIRECTORY ${out})  # at configure time, before the jar's rule has made it
      file(CREATE_LINK ${versioned} ${out}/${ARG_JAR_NAME}.jar SYMBOLIC)
      install(FILES ${jar} DESTINATION share/java RENAME ${versioned})
      install(FILES ${out}/${ARG_JAR_NAME}.jar DESTINATION share/java)
    else()
      install(FILES ${jar} DESTINATION share/java)
    endif()
    set(${target}_JAR ${jar} PARENT_SCOPE)
  else()
    message(STATUS "No JDK or lcm.jar: the Java jar of ${target} (for lcm-spy) is not built")
  endif()
endfunction()
