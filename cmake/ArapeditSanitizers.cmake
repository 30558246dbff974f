# ARAPEDIT_SANITIZE applies to every target so instrumented and plain code never mix.
if(ARAPEDIT_SANITIZE)
  message(STATUS "arapedit: building with -fsanitize=${ARAPEDIT_SANITIZE}")
  # -g1: line tables are all a sanitizer report needs, and full debug info slowed the sanitized
  # builds, most of CI's time, by minutes.
  add_compile_options(-fsanitize=${ARAPEDIT_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${ARAPEDIT_SANITIZE})
  if(ARAPEDIT_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
