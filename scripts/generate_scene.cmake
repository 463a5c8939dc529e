# Writes scenes/dual_psm_needle.xml from models/dual_psm_needle.xml.in and the one-PSM,
# endoscope and needle models. MuJoCo 2.2.2 has no model attachment, so the two PSMs are two
# name-prefixed copies of models/psm.xml.
#   cmake -P scripts/generate_scene.cmake            (writes the shipped scene)
#   cmake -DOUT=/tmp/x.xml -P scripts/generate_scene.cmake
get_filename_component(ROOT "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
if(NOT DEFINED OUT)
  set(OUT "${ROOT}/scenes/dual_psm_needle.xml")
endif()

function(section file name outvar)
  file(READ "${ROOT}/models/${file}" text)
  string(FIND "${text}" "<!-- BEGIN ${name} -->" b)
  string(FIND "${text}" "<!-- END ${name} -->" e)
  if(b EQUAL -1 OR e EQUAL -1)
    message(FATAL_ERROR "models/${file}: no BEGIN/END ${name} markers")
  endif()
  string(LENGTH "<!-- BEGIN ${name} -->" blen)
  math(EXPR start "${b} + ${blen}")
  math(EXPR len "${e} - ${start}")
  string(SUBSTRING "${text}" ${start} ${len} out)
  string(STRIP "${out}" out)
  set(${outvar} "    ${out}" PARENT_SCOPE)
endfunction()

function(prefixed text prefix outvar)
  string(REPLACE "\"psm_" "\"${prefix}_" text "${text}")
  set(${outvar} "${text}" PARENT_SCOPE)
endfunction()

section(psm.xml DEFAULTS DEFAULTS)
section(psm.xml BODY body)
section(psm.xml CONTACT contact)
section(psm.xml ACTUATOR actuator)
section(endoscope.xml BODY ENDOSCOPE)
section(needle.xml BODY NEEDLE)

# RCM 0.15 m from the origin at 30 deg from vertical: (+-0.15 sin 30, 0, 0.15 cos 30).
set(base "<body name=\"psm_base\" pos=\"0 0 0\" euler=\"0 0 0\"")
string(FIND "${body}" "${base}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "models/psm.xml: base body line changed; expected ${base}")
endif()
string(REPLACE "${base}"
  "<body name=\"psm_base\" pos=\"0.075 0 0.12990381056766580\" euler=\"0 0.52359877559829887 0\""
  b1 "${body}")
string(REPLACE "${base}"
  "<body name=\"psm_base\" pos=\"-0.075 0 0.12990381056766580\" euler=\"0 -0.52359877559829887 0\""
  b2 "${body}")
prefixed("${b1}" psm1 PSM1)
prefixed("${b2}" psm2 PSM2)
prefixed("${contact}" psm1 PSM1_CONTACT)
prefixed("${contact}" psm2 PSM2_CONTACT)
prefixed("${actuator}" psm1 PSM1_ACTUATOR)
prefixed("${actuator}" psm2 PSM2_ACTUATOR)

configure_file("${ROOT}/models/dual_psm_needle.xml.in" "${OUT}" @ONLY)
message(STATUS "wrote ${OUT}")
