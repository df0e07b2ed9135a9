// Shared by the test fragment shaders. GS_TAG_OFFSET comes from the injected #define block.

uint tag_value(uint base) { return base + uint(GS_TAG_OFFSET); }
