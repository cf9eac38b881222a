"""What the workflow uses: the case table and case identity (:mod:`.case_table`), the config
and its validation (:mod:`.config`), gathering (:mod:`.gather`), scaling-law fits (:mod:`.scaling`)
and the normalised cost of transport (:mod:`.normalise`)."""
