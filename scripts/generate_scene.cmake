# Writes scenes/dual_psm_needle.xml and scenes/suture_pad.xml from models/dual_psm_needle.xml.in
# and the one-PSM, endoscope and needle models. MuJoCo 2.2.2 has no model attachment, so the
# two PSMs are two name-prefixed copies of models/psm.xml. The suture-pad scene is the same
# plus the tissue pad (models/tissue_pad.xml), and the instruments' contype gains the bit the
# pad's conaffinity has, so that instruments collide with it and the needle does not.
#   cmake -P scripts/generate_scene.cmake            (writes both shipped scenes)
#   cmake -DOUT=/tmp/x.xml [-DVARIANT=pad] -P scripts/generate_scene.cmake
get_filename_component(ROOT "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
if(NOT DEFINED OUT)
  set(outputs "${ROOT}/scenes/dual_psm_needle.xml" default "${ROOT}/scenes/suture_pad.xml" pad)
elseif(DEFINED VARIANT)
  set(outputs "${OUT}" "${VARIANT}")
else()
  set(outputs "${OUT}" default)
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
section(needle.xml ASSETS NEEDLE_ASSETS)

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

section(tissue_pad.xml ASSETS pad_assets)
section(tissue_pad.xml BODY pad_body)
set(plain_defaults "${DEFAULTS}")
list(LENGTH outputs n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET outputs ${i} out)
  list(GET outputs ${j} variant)
  if(variant STREQUAL "pad")
    set(MODEL "suture_pad")
    set(instrument "<geom contype=\"1\" conaffinity=\"1\" condim=\"3\" group=\"2\"")
    string(FIND "${plain_defaults}" "${instrument}" found)
    if(found EQUAL -1)
      message(FATAL_ERROR "models/psm.xml: the dvrk default geom line changed; expected ${instrument}")
    endif()
    string(REPLACE "${instrument}" "<geom contype=\"3\" conaffinity=\"1\" condim=\"3\" group=\"2\""
      DEFAULTS "${plain_defaults}")
    set(PAD_ASSETS "\n  <asset>\n${pad_assets}\n  </asset>")
    set(TISSUE_PAD "\n${pad_body}")
    # A needle in the tissue that no arm holds (a re-grip) is held by the pad (docs/DESIGN.md,
    # "Regrasps in the tissue"): a weld switched like the grasps.
    set(TISSUE_HOLD "
    <!-- The tissue holds a needle in it that no arm holds (a re-grip): switched on where the
         needle is when the last jaws let go, off when jaws take it again. -->
    <weld name=\"tissue_hold\" body1=\"tissue_pad\" body2=\"needle\" active=\"false\"
          solref=\"0.002 1\" solimp=\"0.99 0.999 0.0001\"/>")
  elseif(variant STREQUAL "default")
    set(MODEL "dual_psm_needle")
    set(DEFAULTS "${plain_defaults}")
    set(PAD_ASSETS "")
    set(TISSUE_PAD "")
    set(TISSUE_HOLD "")
  else()
    message(FATAL_ERROR "VARIANT must be default or pad, not ${variant}")
  endif()
  configure_file("${ROOT}/models/dual_psm_needle.xml.in" "${out}" @ONLY)
  message(STATUS "wrote ${out}")
endforeach()
