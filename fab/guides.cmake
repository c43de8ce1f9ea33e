# Assembly guides (issue 6, §6.2) and the assembly order (§6.4): fab/src/guides.cpp,
# fab/src/assembly_order.cpp. nlohmann_json writes guides.json and assembly.json.
list(APPEND PAPERCRAFT_FAB_SOURCES src/guides.cpp src/assembly_order.cpp src/fabrication.cpp)
list(APPEND PAPERCRAFT_FAB_PRIVATE_DEPS nlohmann_json::nlohmann_json)
