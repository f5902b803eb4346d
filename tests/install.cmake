# cmake --install (binary, man page, worlds) into a prefix and a DESTDIR, run
# with no source tree present; the man page formats cleanly and documents
# every subcommand, option and exit status
microga_script_test(install install.sh)
set_tests_properties(install PROPERTIES TIMEOUT 900)
microga_script_test(manpage manpage.sh)
set_tests_properties(manpage PROPERTIES SKIP_RETURN_CODE 77)
# microga --help, each subcommand's --help and the man page's synopsis agree
microga_script_test(help_agree help_agree.sh)
# the documents against the shipped worlds, gen-maze and scripts/test
microga_script_test(docs_agree docs_agree.sh)
