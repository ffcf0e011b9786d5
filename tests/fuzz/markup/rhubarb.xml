<!-- Lip sync from Rhubarb Lip Sync's mouth cues:
       rhubarb -f json -o bob_me_wow.json bob_me_wow.wav
     Its shapes (A closed for M B P, B teeth, C open, D wide open, E rounded,
     F puckered, G F/V, H L, X rest) become visemes, and mien's
     coarticulation blends them (instead of holding each drawing). TSV
     output (rhubarb -f tsv) reads the same. Add audio="bob_me_wow.wav". -->
<PHONEME time="0" rhubarb="bob_me_wow.json"/>
