<PHONEME time="0" rhubarb="milliseconds.tsv"/>
