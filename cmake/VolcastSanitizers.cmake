# ASan + UBSan for the CPU code (the sanitizer preset; part of .ci/run).
if(VOLCAST_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:${_san}>)
  add_link_options(${_san})
endif()
