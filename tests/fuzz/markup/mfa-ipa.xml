<!-- Lip sync from a Montreal Forced Aligner 3.x alignment with an IPA
     model (english_mfa): the TextGrid has "utterances", "words" and "phones"
     tiers; the phones tier is found by name (or give tier="..."). Labels such
     as ej aj iː tʰ and spn go through the same IPA route as espeak-ng's
     phonemes. Add audio="take.wav" to play the recording in `mien speak`,
     and try `mien export mfa-ipa.xml --format livelink-csv -o take.csv`. -->
<PHONEME time="0.5" textgrid="maybe-bob.TextGrid" tier="phones"/>
<MOVEMENT channel="emotion" time="3.4" duration="1.5" zygomatic_major="0.6"/>
