target_sources(primer PRIVATE)
