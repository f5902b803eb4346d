# Plans and the gene codec (base/plan.c): encoding and decoding a move.
microga_unit_test(test_codec test_codec.c)
