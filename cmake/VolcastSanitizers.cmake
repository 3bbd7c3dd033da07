# ASan + UBSan for the CPU code (the sanitize preset; part of scripts/test.sh and so of .ci/run).
# UBSan findings abort (no recovery) so ctest sees them as failures.
if(VOLCAST_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Quoted: the list stays one generator expression (unquoted, its ';' would split it).
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:${_san}>")
  # GCC 12's -Wmaybe-uninitialized gives false positives under ASan's instrumentation (seen in
  # Boost.Beast's basic_parser::content_length_unchecked, a boost::optional returned as none);
  # the release/ci builds keep the warning as an error, so nothing real goes unseen.
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>")
  add_link_options(${_san})
endif()
