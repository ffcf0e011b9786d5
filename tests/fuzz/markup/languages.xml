<!-- Every espeak-ng voice gets lip sync through IPA: no table per language. -->
<PHONEME time="0" text="Good morning, how are you?" voice="en-gb"/>
<PHONEME time="2.5" text="Guten Morgen, wie geht es dir?" voice="de"/>
<PHONEME time="5" text="Bonjour, comment allez-vous ?" voice="fr"/>
<PHONEME time="7.5" text="Buenos días, ¿cómo estás?" voice="es" rate="150"/>
<PHONEME time="10.5" text="Hyvää huomenta, mitä kuuluu?" voice="fi"/>
