# Plans and the gene codec (base/plan.c): encoding and decoding a move.
microga_unit_test(test_codec test_codec.c)
microga_script_test(chromosome_codec chromosome_codec.sh)
