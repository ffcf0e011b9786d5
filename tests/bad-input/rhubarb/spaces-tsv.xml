<PHONEME time="0" rhubarb="spaces.tsv"/>
