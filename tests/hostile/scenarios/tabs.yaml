robot:
	type: two_link_planar
