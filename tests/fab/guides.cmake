# Assembly guides (§6.2) and the assembly order (§6.4): fixtures and the three example scenes,
# with and without their supports.
papercraft_add_gtest(test_guides SOURCES test_guides.cpp test_assembly_order.cpp LIBS papercraft::fab papercraft::model papercraft::sim
  LABELS integration)
